<?xml version="1.0" encoding="utf-8"?>
<!-- A dense, nearly white cumulus (the cloud of cloud.xml at 13x its density, albedo 0.995, seen from close):
     light scatters dozens of times before it leaves, the regime where the number of
     continuations per medium vertex matters most. Lit by a low sun and a blue sky. The density
     is procedural: generate it once with
         ./build/ears generate-cloud scenes/cloud.vdb
     (the tests generate their own copy in a temporary folder). Mitsuba 3 dialect. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="384"/>
    <default name="density" value="80"/>
    <default name="albedo" value="0.995"/>

    <integrator type="volpath">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <medium type="heterogeneous" id="cloud">
        <volume name="density" type="gridvolume">
            <string name="filename" value="cloud.vdb"/>
        </volume>
        <float name="scale" value="$density"/>
        <rgb name="albedo" value="$albedo"/>
        <phase type="hg"><float name="g" value="0.7"/></phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0.3, 0.8, 3.3" target="0, 1.0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <!-- the cloud's bounding box, an index-matched boundary -->
    <shape type="cube">
        <transform name="to_world"><scale x="2" y="1" z="1.4"/><translate y="1"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="cloud"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world"><scale value="60"/><rotate x="1" angle="-90"/><translate y="-1.5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.25, 0.3, 0.2"/></bsdf>
    </shape>

    <emitter type="directional">
        <vector name="direction" x="-0.6" y="-0.5" z="-0.4"/>
        <rgb name="irradiance" value="6, 5.5, 4.8"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.25, 0.4, 0.7"/>
    </emitter>
</scene>
