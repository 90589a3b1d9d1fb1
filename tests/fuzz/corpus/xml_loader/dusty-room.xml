<?xml version="1.0" encoding="utf-8"?>
<!-- Light shafts: sunlight through a window into a dusty room. The dust is a homogeneous,
     forward-scattering medium bounded by an index-matched (null) box just inside the
     walls, so sunlight reaches the window through clear air and scatters only inside.
     The camera sits in the dust. Mitsuba 3 dialect, no external files. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="384"/>
    <default name="dust" value="0.12"/>

    <integrator type="volpath">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <medium type="homogeneous" id="dust">
        <rgb name="sigma_t" value="$dust"/>
        <rgb name="albedo" value="0.95"/>
        <phase type="hg"><float name="g" value="0.6"/></phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world">
            <lookat origin="-2.6, -0.4, 2.6" target="1, -0.6, -1" up="0, 1, 0"/>
        </transform>
        <ref name="medium" id="dust"/>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="wall"><rgb name="reflectance" value="0.7, 0.65, 0.6"/></bsdf>
    <bsdf type="diffuse" id="floor"><rgb name="reflectance" value="0.4, 0.3, 0.2"/></bsdf>

    <!-- room [-3,3] x [-1.5,1.5] x [-3,3]; floor, ceiling, three solid walls -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="3"/><rotate x="1" angle="-90"/><translate y="-1.5"/></transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="3"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><translate z="-3"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><rotate y="1" angle="180"/><translate z="3"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="1.5"/><rotate y="1" angle="90"/><translate x="-3"/></transform>
        <ref id="wall"/>
    </shape>

    <!-- the wall at x = +3 (facing -x) with a window z in [-1, 1], y in [-0.3, 0.9]:
         four pieces around the opening -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="0.3"/><rotate y="1" angle="-90"/><translate x="3" y="1.2"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="3" y="0.6"/><rotate y="1" angle="-90"/><translate x="3" y="-0.9"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1" y="0.6"/><rotate y="1" angle="-90"/><translate x="3" y="0.3" z="2"/></transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1" y="0.6"/><rotate y="1" angle="-90"/><translate x="3" y="0.3" z="-2"/></transform>
        <ref id="wall"/>
    </shape>

    <!-- the dust: a null-bounded box just inside the room -->
    <shape type="cube">
        <transform name="to_world"><scale x="2.99" y="1.49" z="2.99"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="dust"/>
    </shape>

    <!-- a low sun shining in through the window, and a dim sky -->
    <emitter type="directional">
        <vector name="direction" x="-1" y="-0.55" z="0.25"/>
        <rgb name="irradiance" value="12, 10, 7"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.05, 0.07, 0.1"/>
    </emitter>
</scene>
