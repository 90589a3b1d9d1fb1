<scene version="0.6.0">
  <integrator type="path"><integer name="maxDepth" value="5"/><integer name="rrDepth" value="2"/></integrator>
  <bsdf type="diffuse" id="d"><spectrum name="reflectance" value="400:0.2, 700:0.8"/></bsdf>
  <shape type="sphere"><float name="radius" value="1"/><ref id="d"/>
    <transform name="toWorld"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform></shape>
  <emitter type="constant"><spectrum name="radiance" value="1"/></emitter>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="toWorld"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="mitchell"/></film></sensor>
</scene>
