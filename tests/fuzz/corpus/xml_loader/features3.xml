<scene version="3.0.0">
  <default name="r" value="0.5"/>
  <integrator type="volpath"><integer name="max_depth" value="8"/></integrator>
  <include filename="include.xml"/>
  <bsdf type="twosided" id="two"><bsdf type="roughconductor"><float name="alpha" value="$r"/></bsdf></bsdf>
  <bsdf type="blendbsdf" id="blend"><float name="weight" value="0.3"/>
    <bsdf type="plastic"/><bsdf type="dielectric"/></bsdf>
  <bsdf type="mask" id="mask"><float name="opacity" value="0.5"/><ref id="included"/></bsdf>
  <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="1, 2, 3"/>
    <rgb name="albedo" value="0.9"/><phase type="hg"><float name="g" value="0.4"/></phase></medium>
  <medium type="heterogeneous" id="smoke"><volume name="density" type="gridvolume">
    <string name="filename" value="grid.vol"/></volume><float name="scale" value="2"/>
    <phase type="blendphase"><float name="weight" value="0.5"/><phase type="rayleigh"/>
    <phase type="isotropic"/></phase></medium>
  <shape type="obj"><string name="filename" value="mesh.obj"/><ref id="two"/></shape>
  <shape type="cube"><bsdf type="null"/><ref name="interior" id="smoke"/>
    <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="30"/></transform></shape>
  <shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.3"/>
    <ref id="blend"/><ref name="exterior" id="fog"/></shape>
  <shape type="rectangle"><ref id="mask"/><emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>
  <shape type="disk"><bsdf type="thindielectric"/></shape>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="0,4,0" target="0,0,0"/></transform></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <sensor type="perspective"><float name="fov" value="45"/><ref name="medium" id="fog"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="gaussian"/></film>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler></sensor>
</scene>
