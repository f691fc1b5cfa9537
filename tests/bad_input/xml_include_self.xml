<!-- expect: 2 xml_include_self.xml: <include> nested deeper than 15 levels -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <include filename="xml_include_self.xml"/>
</scene>
