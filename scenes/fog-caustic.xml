<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell box filled with fog. A disk light under the ceiling shines on a glass
     sphere, which focuses it into a volumetric caustic: a bright cone of light in the fog
     below the sphere. The camera sits in the fog; the glass interior is clear (its shape
     declares the fog as exterior and no interior). Mitsuba 3 dialect, no external files. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="384"/>
    <default name="fog" value="0.15"/>
    <!-- The light's radius and radiance: a smaller, brighter light of the same power makes
         the caustic's paths rarer and brighter (docs/performance.md, "A smaller light"). -->
    <default name="light_radius" value="0.3"/>
    <default name="light_radiance" value="14, 12, 9"/>

    <integrator type="volpath">
        <integer name="max_depth" value="-1"/>
    </integrator>

    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="$fog"/>
        <rgb name="albedo" value="0.9"/>
        <phase type="hg">
            <float name="g" value="0.3"/>
        </phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <ref name="medium" id="fog"/>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.73"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.63, 0.065, 0.05"/></bsdf>
    <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.14, 0.45, 0.091"/></bsdf>

    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
        <ref id="green"/>
    </shape>

    <!-- glass sphere: clear inside, fog outside -->
    <shape type="sphere">
        <point name="center" x="0" y="-0.15" z="0"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric"/>
        <ref name="exterior" id="fog"/>
    </shape>

    <!-- a disk light under the ceiling above the sphere: through the glass it focuses
         into a caustic on the floor and a bright cone in the fog -->
    <shape type="disk">
        <transform name="to_world">
            <scale value="$light_radius"/><rotate x="1" angle="90"/><translate y="0.98"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="$light_radiance"/></emitter>
    </shape>
</scene>
