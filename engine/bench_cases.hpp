// The scenes `hysim bench physics` times, as instructor case files with a fixed seed and fixed
// pathologies (a session builds them exactly as it builds any case); tests reuse them.
#pragma once

namespace hysim::engine {

inline constexpr const char* kMyomaBenchCase = R"(format = 1
title = "bench: myoma"
briefing = "Benchmark scene."
seed = 2
[task]
kind = "inspect"
[[pathology]]
type = "myoma"
figo = 1
location = "posterior"
diameter_mm = 8
intramural_fraction = 0.3
)";
inline constexpr const char* kPolypBenchCase = R"(format = 1
title = "bench: polyp"
briefing = "Benchmark scene."
seed = 2
[task]
kind = "inspect"
[[pathology]]
type = "polyp"
location = "fundus"
base = "sessile"
length_mm = 10
widths_mm = [7, 6]
)";

// The resection `hysim bench physics` times: the demonstration carving this FIGO 1 myoma.
inline constexpr const char* kResectBenchCase = R"(format = 1
title = "bench: resection"
briefing = "Benchmark scene."
seed = 1
[task]
kind = "resect"
[organ]
ap_depth_mm = 20
[[pathology]]
type = "myoma"
figo = 1
location = "anterior"
diameter_mm = 12
intramural_fraction = 0.35
)";

}  // namespace hysim::engine
