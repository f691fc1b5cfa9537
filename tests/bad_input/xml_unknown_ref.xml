<!-- expect: 2 xml_unknown_ref.xml:7:26: <ref id="nowhere">: no object has this id (none are defined) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere"><ref id="nowhere"/></shape>
</scene>
