<!-- expect: 2 xml_conductor_not_bundled.xml:7:49: <bsdf type="conductor">: Mitsuba conductor material `Unobtainium` is not bundled with prism (prism bundles Mitsuba's `Cu`, `Cu_palik`, `Ni_palik` and `none`; give `eta` and `k` spectra (.spd files) instead) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere"><bsdf type="conductor"><string name="material" value="Unobtainium"/></bsdf></shape>
</scene>
