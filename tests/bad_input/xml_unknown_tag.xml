<!-- expect: 2 xml_unknown_tag.xml:7:5: unsupported XML element <teapot> (expected one of: scene, bsdf, emitter, film, integrator, sensor, sampler, shape, texture, rfilter, medium, phase, volume, float, integer, boolean, string, point, vector, rgb, spectrum, transform, ref, include, default, path, alias) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <teapot/>
</scene>
