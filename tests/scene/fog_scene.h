// A small Mitsuba 3 scene for the media-loading tests: a homogeneous medium "fog" (declared
// on line 3, which the tests of load warnings check), a 4 x 4 camera at z = 30 looking at
// the origin, and the test's own elements.
#pragma once

#include <string>

namespace ears::test {

// `body`: elements after the sensor; `sensorExtra`: elements inside it (its medium).
inline std::string fogSceneXml(const std::string& body, const std::string& sensorExtra = "") {
    return R"(<scene version="3.0.0">
  <integrator type="volpath"/>
  <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="1"/></medium>
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 30" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>)" +
           sensorExtra + R"(
  </sensor>)" +
           body + "\n</scene>";
}

}  // namespace ears::test
