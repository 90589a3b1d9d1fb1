<scene version="3.0.0"><default name="fuzzdefine" value="0"/>
  <shape type="sphere"><float name="radius" value="$fuzzdefine"/>
    <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></scene>
