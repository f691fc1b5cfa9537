<!-- expect: 2 xml_no_version.xml:2:1: the root element <scene> has no `version` attribute (Mitsuba 3 scenes start with <scene version="3.0.0">) -->
<scene>
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
</scene>
