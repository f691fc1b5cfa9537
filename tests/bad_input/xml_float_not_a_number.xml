<!-- expect: 2 xml_float_not_a_number.xml:7:54: could not parse `abc` as a number -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere"><float name="radius" value="abc"/></shape>
</scene>
