<?xml version="1.0" encoding="utf-8"?>
<!-- prism: a metal close-up for the throughput measurements (docs/throughput.md, item 11): the
     copper scene of tests/fixtures/mitsuba/rgb_copper.xml at a 14° field of view, so that the
     rough copper sphere (Beckmann alpha 0.2, a microfacet lobe per sample) fills most of the
     frame. -->
<scene version="3.0.0">
    <default name="spp" value="4096"/>
    <default name="res" value="128"/>
    <default name="seed" value="0"/>
    <default name="sampler" value="multijitter"/>

    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="0"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="14"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2.5, 5" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="$seed"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" x="2.5" y="4" z="3"/>
        <spectrum name="intensity" value="360:30, 450:34, 550:40, 650:46, 750:50, 830:52"/>
    </emitter>

    <shape type="sphere">
        <float name="radius" value="1"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="12"/>
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="360:0.35, 400:0.35, 500:0.42, 600:0.45, 700:0.47, 830:0.47"/>
        </bsdf>
    </shape>
</scene>
