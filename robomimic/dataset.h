#pragma once
// Datasets of recorded episodes in robomimic's HDF5 layout (docs/hdf5.md has every dataset,
// shape, dtype and attribute), written and read in this one place for the command line
// (`ltldmp record`, the robot kind) and the Python package (ltldmp.sim.export_hdf5 /
// load_hdf5):
//
//   data                 attributes total (int64: the samples of all demos) and env_args (a
//                        JSON string: env_name, type, env_kwargs)
//   data/demo_<i>        i = 0..n-1; attribute num_samples (int64: N) and any integer
//                        attributes of the demo (ltldmp writes layout_seed)
//     actions            N x A  float64
//     rewards            N      float64
//     dones              N      int64 (0 or 1)
//     states             N x S  float64, the simulator state before each action
//     obs/<key>          N x ... float64, or uint8 N x H x W x 3 for a camera image
//     next_obs/<key>     the same after each action (optional)
//   mask/train, mask/valid   fixed-length byte strings: the names of the demos in each split
//
// Files are written atomically (base/atomic_file.h) and never replace an existing file unless
// the caller asks. The reader accepts what h5py and robomimic's own scripts write: any integer
// or float type where numbers are expected (converted to float64), h5py's booleans for dones,
// fixed- or variable-length strings; it needs only data/demo_<i>/actions with N >= 1 and checks
// that every other dataset there has N rows. Every error names the file and the dataset.
// This library knows nothing of scenes or learning: experiments/ maps episodes onto it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ltldmp::robomimic {

/// An array of any number of dimensions, row-major; shape[0] is the sample axis.
template <typename T>
struct Array {
  std::vector<std::size_t> shape;
  std::vector<T> values;

  std::size_t rows() const { return shape.empty() ? 0 : shape[0]; }
  /// Values per sample: the product of shape[1..] (1 for a vector).
  std::size_t row_size() const {
    std::size_t size = 1;
    for (std::size_t i = 1; i < shape.size(); ++i) size *= shape[i];
    return size;
  }
  /// Sample `row`'s values start at values[row * row_size()].
  const T* row(std::size_t index) const { return values.data() + index * row_size(); }
};
using FloatArray = Array<double>;
using ByteArray = Array<std::uint8_t>;

/// One episode (robomimic's "demo"): N steps.
struct Demo {
  /// obs/<key>: N x ... numbers; images: obs/<key> as uint8 N x H x W x 3.
  std::map<std::string, FloatArray> obs;
  std::map<std::string, ByteArray> images;
  /// next_obs/<key>: the observation after each action; both empty: no next_obs group.
  std::map<std::string, FloatArray> next_obs;
  std::map<std::string, ByteArray> next_images;
  FloatArray actions;               // N x A
  std::vector<double> rewards;      // N
  std::vector<std::int64_t> dones;  // N, 0 or 1
  FloatArray states;                // N x S (the reader leaves it empty when absent)
  /// Integer attributes of data/demo_<i> besides num_samples (the reader returns the scalar
  /// integer ones it finds).
  std::map<std::string, std::int64_t> attributes;
  /// The group's name in the file the reader found it in ("demo_<i>", which the mask lists);
  /// the writer ignores it and names demo i "demo_<i>".
  std::string name;

  std::size_t samples() const { return actions.rows(); }
};

struct Dataset {
  std::string env_args;     // data's env_args attribute, JSON text ("" when absent on reading)
  std::vector<Demo> demos;  // data/demo_0, data/demo_1, ...
  /// mask/train and mask/valid: demo names ("demo_<i>"); both empty: no mask group.
  std::vector<std::string> train;
  std::vector<std::string> valid;
};

/// "demo_<index>".
std::string DemoName(std::size_t index);

/// Sets dataset->train and ->valid: the last round(valid_fraction * n) demos are valid (at least
/// one when valid_fraction > 0 and n >= 2, at most n - 1), the others train; in index order, so
/// the split is the same on every run. Throws base::InputError for a fraction outside [0, 1).
void SplitTrainValid(double valid_fraction, Dataset* dataset);

/// Checks `dataset` as WriteDataset writes it: at least one demo; per demo N >= 1 actions (N x A,
/// A >= 1), N rewards and dones (0 or 1), states N x S (S >= 1), every obs N x ... (images N x H x
/// W x 3), next_obs with the same keys and shapes as obs or none, finite numbers, keys that are
/// plain names (letters, digits, '_', '.', '-'), mask names of existing demos, each demo in at
/// most one split. Throws base::InputError naming "demo_<i>" and the dataset.
void ValidateDataset(const Dataset& dataset);

/// Writes `dataset` to `path` atomically (ValidateDataset first, nothing written if it throws).
/// Throws base::InputError when `path` exists and `overwrite` is false or it is a folder, and
/// std::runtime_error naming the file when HDF5 cannot write it.
void WriteDataset(const std::filesystem::path& path, const Dataset& dataset,
                  bool overwrite = false);

/// Reads a file in the layout above. Throws base::InputError naming the file (and the group,
/// dataset or attribute) when it is missing, not an HDF5 file, has no group `data` or no demo,
/// a demo without actions, a dataset of the wrong rank, row count or type, a non-finite number,
/// a num_samples or total that disagrees with the datasets, or a mask naming an unknown demo.
/// Demos are read in the order of their index; groups of `data` not named demo_<i> are ignored.
Dataset ReadDataset(const std::filesystem::path& path);

}  // namespace ltldmp::robomimic
