// The results document (docs/RESULTS.md) of the studies: setup, verdicts, the tables of every
// study and the figures, with the sections other commands contribute (util/report_sections.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ompl_ddp/bench/studies.h"
#include "ompl_ddp/bench/verdicts.h"

namespace ompl_ddp::bench {

/// The Markdown document of the studies. `figures_dir` is relative to the document; figures
/// are referenced only when `with_figures`, each scene's 3-D page (figures/view_<scene>_studies.html)
/// only when `with_pages`. `sections` are (id, markdown) pairs placed at the
/// sections marker.
std::string formatResultsDocument(const std::vector<SceneStudies>& scenes, const VerdictRules& rules,
                                  const std::string& command, double seconds, bool with_figures, bool with_pages,
                                  const std::vector<std::pair<std::string, std::string>>& sections);

}  // namespace ompl_ddp::bench
