<!-- expect: 2 xml_root_not_scene.xml:2:1: the root element is <bsdf>, not <scene> -->
<bsdf version="3.0.0" type="diffuse"/>
