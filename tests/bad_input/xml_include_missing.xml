<!-- expect: 2 xml_include_missing.xml:7:24: cannot read included file `tests/bad_input/no_such_include.xml`: No such file or directory (os error 2) -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <integrator type="direct"/>
    <include filename="no_such_include.xml"/>
</scene>
