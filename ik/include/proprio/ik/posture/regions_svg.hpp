// Side-section drawing of the paper's regions in both readings (docs/posture.svg), generated
// from the same functions the classifier uses so the picture cannot drift from the code.
#pragma once

#include <string>

namespace proprio::ik::posture {

// Two panels (printed formulas | sensible reading) for a standing head height h_m, sampled
// on a grid and coloured by region, with the boundary curves drawn on top. Not for the hot path.
[[nodiscard]] std::string RegionsSvg(float h_m);

}  // namespace proprio::ik::posture
