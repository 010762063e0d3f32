#pragma once
// One line per dataset of the analysis file (analysis/results_io.h), written
// as its "description" attribute so that the file says what it holds
// without this code: h5py's f[name].attrs["description"].
#include <hdf5.h>

#include <string>

namespace shakebox::analysis {

// The description of the dataset at `path` ("/flux/height_cm"); "" when the
// table has none (tests/analysis/test_descriptions.cpp fails then).
std::string datasetDescription(const std::string& path);

// Writes every dataset's description into the open file `file` (path for
// messages).
void describeDatasets(hid_t file, const std::string& path);

}  // namespace shakebox::analysis
