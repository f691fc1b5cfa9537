<!-- expect: 2 xml_unknown_bsdf.xml:7:26: <bsdf type="velvet">: BSDF `velvet` is not supported (prism reads diffuse, roughconductor, conductor, plastic, roughplastic and twosided) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <shape type="sphere"><bsdf type="velvet"/></shape>
</scene>
