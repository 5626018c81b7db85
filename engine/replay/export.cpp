#include "error.h"
#include "replay/report.h"

namespace locshade::replay {

void writeEditedScene(const std::filesystem::path& path, const scene::Scene&, const Shot&,
                      const Editor&) {
  throw Error("--export " + path.string() + ": the edited-scene export is not built yet",
              Error::Kind::Runtime);
}

}  // namespace locshade::replay
