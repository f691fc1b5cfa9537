<!-- expect: 2 xml_undefined_parameter.xml:7:54: undefined parameter `$size` (define it with <default name="size" value="…"/> or on the command line with -D size=VALUE) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere"><float name="radius" value="$size"/></shape>
</scene>
