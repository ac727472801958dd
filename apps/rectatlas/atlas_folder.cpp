#include "atlas_folder.h"

#include <rectatlas/mesh/error.h>

namespace rectatlas::cli {

AtlasFolder read_atlas_folder(const std::filesystem::path& dir) {
  throw InputError(dir.string(), 0, "", "reading an atlas folder is not built yet");
}

}  // namespace rectatlas::cli
