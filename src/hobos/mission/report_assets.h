#pragma once
// The files report.html is made of, embedded at configure time
// (cmake/HobosReportAssets.cmake): three.js's module build and its OrbitControls, at the
// version web/package-lock.json pins, and the page's own script and style from web/.

#include <string_view>

namespace hobos::mission::report_assets {

[[nodiscard]] std::string_view threeVersion();
[[nodiscard]] std::string_view threeCoreModule();      // build/three.core.min.js
[[nodiscard]] std::string_view threeModule();          // build/three.module.min.js
[[nodiscard]] std::string_view orbitControlsModule();  // examples/jsm/controls/OrbitControls.js
[[nodiscard]] std::string_view pageErrorCapture();     // web/report_errors.js (a classic script)
[[nodiscard]] std::string_view pageScript();           // web/report.js (a module)
[[nodiscard]] std::string_view pageStyle();            // web/report.css

}  // namespace hobos::mission::report_assets
