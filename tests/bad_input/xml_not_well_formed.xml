<!-- expect: 2 xml_not_well_formed.xml:8:1: not well-formed XML: expected 'shape' tag, not 'scene' at 8:1 -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere">
</scene>
