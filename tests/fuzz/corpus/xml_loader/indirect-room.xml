<?xml version="1.0" encoding="utf-8"?>
<!-- Hard indirect light: a room whose only light shines upwards behind a partition, so
     everything the camera sees is lit after two or more bounces. The case where roulette
     and splitting decisions matter most. Mitsuba 3 dialect, no external files. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="320"/>
    <default name="height" value="240"/>
    <default name="rrs" value="classic"/>

    <integrator type="path">
        <integer name="max_depth" value="40"/>
        <string name="rrsStrategy" value="$rrs"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="65"/>
        <transform name="to_world">
            <lookat origin="-2.6, 0.2, 2.6" target="0.8, -0.2, -0.8" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="plaster"><rgb name="reflectance" value="0.75, 0.72, 0.68"/></bsdf>
    <bsdf type="diffuse" id="floor"><rgb name="reflectance" value="0.45, 0.35, 0.25"/></bsdf>

    <!-- room [-3,3] x [-1.5,1.5] x [-3,3] -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="3"/><rotate x="1" angle="-90"/><translate y="-1.5"/></transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="3"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate z="-3"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><rotate y="1" angle="180"/><translate z="3"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><rotate y="1" angle="90"/><translate x="-3"/></transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><rotate y="1" angle="-90"/><translate x="3"/></transform>
        <ref id="plaster"/>
    </shape>

    <!-- a partition near the right wall, open at the top, hiding the light -->
    <shape type="cube">
        <transform name="to_world"><scale x="0.05" y="1.1" z="2.2"/><translate x="1.9" y="-0.4" z="-0.5"/></transform>
        <ref id="plaster"/>
    </shape>
    <!-- the light: behind the partition, facing the ceiling -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.3" y="1.2"/><rotate x="1" angle="-90"/><translate x="2.45" y="-1.2" z="-0.5"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="30, 27, 22"/></emitter>
    </shape>

    <!-- furniture: a glossy sphere and a diffuse box -->
    <shape type="sphere">
        <point name="center" x="-0.6" y="-1.0" z="-1.2"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.2, 0.3, 0.6"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale x="0.45" y="0.45" z="0.45"/><rotate y="1" angle="25"/><translate x="0.4" y="-1.05" z="0.6"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.25, 0.2"/></bsdf>
    </shape>
</scene>
