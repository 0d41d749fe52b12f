#include "robomimic/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "base/input_error.h"
#include "tests/support/error_message.h"
#include "tests/support/scratch_dir.h"

namespace ltldmp::robomimic {
namespace {

using ::ltldmp::test::ExpectContainsAll;
using ::ltldmp::test::ScratchDir;
using ::ltldmp::test::ThrowMessage;

FloatArray Numbers(std::vector<std::size_t> shape, double start) {
  FloatArray array;
  array.shape = std::move(shape);
  std::size_t count = 1;
  for (std::size_t n : array.shape) count *= n;
  for (std::size_t i = 0; i < count; ++i) array.values.push_back(start + 0.1 * i - 1e-17 * i);
  return array;
}

// A demo of n steps with every kind of dataset: 2-D and 1-D observations, an image stack,
// next_obs, an attribute.
Demo MakeDemo(std::size_t n, double start, bool with_image) {
  Demo demo;
  demo.actions = Numbers({n, 6}, start);
  for (std::size_t i = 0; i < n; ++i) {
    demo.rewards.push_back(-0.5 * i);
    demo.dones.push_back(i + 1 == n ? 1 : 0);
  }
  demo.states = Numbers({n, 11}, start + 100);
  demo.obs["tool_pose"] = Numbers({n, 6}, start + 1);
  demo.obs["balls"] = Numbers({n}, start + 2);
  demo.next_obs["tool_pose"] = Numbers({n, 6}, start + 3);
  demo.next_obs["balls"] = Numbers({n}, start + 4);
  if (with_image) {
    ByteArray image;
    image.shape = {n, 4, 5, 3};
    for (std::size_t i = 0; i < n * 60; ++i) image.values.push_back(static_cast<std::uint8_t>(i));
    demo.images["overview_image"] = image;
    demo.next_images["overview_image"] = image;
  }
  demo.attributes["layout_seed"] = 7000000001LL + static_cast<std::int64_t>(n);
  return demo;
}

Dataset MakeDataset() {
  Dataset dataset;
  dataset.env_args = R"({"env_name":"pour","type":4,"env_kwargs":{"carrier":"pr2"}})";
  dataset.demos.push_back(MakeDemo(5, 0.25, true));
  dataset.demos.push_back(MakeDemo(3, -2.0, false));
  dataset.demos.push_back(MakeDemo(1, 9.0, false));
  SplitTrainValid(0.34, &dataset);
  return dataset;
}

template <typename T>
void ExpectSameArray(const Array<T>& expected, const Array<T>& actual, const std::string& what) {
  EXPECT_EQ(expected.shape, actual.shape) << what;
  EXPECT_EQ(expected.values, actual.values) << what;  // bit-equal: float64 all the way
}

void ExpectSameDemo(const Demo& expected, const Demo& actual) {
  ExpectSameArray(expected.actions, actual.actions, "actions");
  EXPECT_EQ(expected.rewards, actual.rewards);
  EXPECT_EQ(expected.dones, actual.dones);
  ExpectSameArray(expected.states, actual.states, "states");
  ASSERT_EQ(expected.obs.size(), actual.obs.size());
  for (const auto& [key, array] : expected.obs) ExpectSameArray(array, actual.obs.at(key), key);
  ASSERT_EQ(expected.next_obs.size(), actual.next_obs.size());
  for (const auto& [key, array] : expected.next_obs) {
    ExpectSameArray(array, actual.next_obs.at(key), "next " + key);
  }
  ASSERT_EQ(expected.images.size(), actual.images.size());
  for (const auto& [key, array] : expected.images) {
    ExpectSameArray(array, actual.images.at(key), key);
  }
  ASSERT_EQ(expected.next_images.size(), actual.next_images.size());
  EXPECT_EQ(expected.attributes, actual.attributes);
}

TEST(RobomimicDataset, RoundTripIsExact) {
  ScratchDir dir;
  const Dataset dataset = MakeDataset();
  const std::string path = dir.File("demos.hdf5");
  WriteDataset(path, dataset);
  const Dataset read = ReadDataset(path);
  EXPECT_EQ(read.env_args, dataset.env_args);
  ASSERT_EQ(read.demos.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    ExpectSameDemo(dataset.demos[i], read.demos[i]);
    EXPECT_EQ(read.demos[i].name, DemoName(i));
  }
  EXPECT_EQ(read.train, (std::vector<std::string>{"demo_0", "demo_1"}));
  EXPECT_EQ(read.valid, (std::vector<std::string>{"demo_2"}));
  // Only the file: the temporary one was renamed over it.
  EXPECT_EQ(dir.List(), std::vector<std::string>{"demos.hdf5"});
}

TEST(RobomimicDataset, NoMaskWithoutSplits) {
  ScratchDir dir;
  Dataset dataset = MakeDataset();
  dataset.train.clear();
  dataset.valid.clear();
  WriteDataset(dir.File("a.hdf5"), dataset);
  const Dataset read = ReadDataset(dir.File("a.hdf5"));
  EXPECT_TRUE(read.train.empty());
  EXPECT_TRUE(read.valid.empty());
}

TEST(RobomimicDataset, SplitTrainValidIsDeterministicAndKeepsBothSidesNonEmpty) {
  Dataset dataset;
  dataset.demos.resize(10);
  SplitTrainValid(0.2, &dataset);
  EXPECT_EQ(dataset.valid, (std::vector<std::string>{"demo_8", "demo_9"}));
  EXPECT_EQ(dataset.train.size(), 8u);
  SplitTrainValid(0.01, &dataset);  // rounds to 0, but a fraction > 0 asks for a valid demo
  EXPECT_EQ(dataset.valid, std::vector<std::string>{"demo_9"});
  SplitTrainValid(0.0, &dataset);
  EXPECT_TRUE(dataset.valid.empty());
  EXPECT_EQ(dataset.train.size(), 10u);
  dataset.demos.resize(2);
  SplitTrainValid(0.9, &dataset);
  EXPECT_EQ(dataset.train, std::vector<std::string>{"demo_0"});
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { SplitTrainValid(1.0, &dataset); }),
            "valid_fraction: expected a number in [0, 1), got 1");
}

TEST(RobomimicDataset, RefusesToOverwriteUnlessAsked) {
  ScratchDir dir;
  const std::string path = dir.File("demos.hdf5");
  WriteDataset(path, MakeDataset());
  Dataset other = MakeDataset();
  other.demos.pop_back();
  other.train = {"demo_0"};
  other.valid = {"demo_1"};
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { WriteDataset(path, other); }),
            path + ": exists; pass overwrite to replace it");
  EXPECT_EQ(ReadDataset(path).demos.size(), 3u);
  WriteDataset(path, other, /*overwrite=*/true);
  EXPECT_EQ(ReadDataset(path).demos.size(), 2u);
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { WriteDataset(dir.path(), other, true); }),
            dir.path().string() + ": is a folder, expected a file name");
}

TEST(RobomimicDataset, WriterRefusesMalformedDemosNamingThem) {
  ScratchDir dir;
  const std::string path = dir.File("bad.hdf5");
  auto message = [&](auto change) {
    Dataset dataset = MakeDataset();
    change(dataset);
    return ThrowMessage<base::InputError>([&] { WriteDataset(path, dataset); });
  };
  EXPECT_EQ(message([](Dataset& d) { d.demos.clear(); }), "dataset: expected at least one demo");
  EXPECT_EQ(message([](Dataset& d) { d.demos[1].rewards.pop_back(); }),
            "demo_1/rewards: expected 3 values (one per action), got 2");
  EXPECT_EQ(message([](Dataset& d) { d.demos[0].dones[2] = 2; }),
            "demo_0/dones: expected 0 or 1, got 2 at index 2");
  EXPECT_EQ(message([](Dataset& d) {
              d.demos[2].states = Numbers({2, 4}, 0);
            }),
            "demo_2/states: expected shape (1, S) with S >= 1, got (2, 4)");
  EXPECT_EQ(message([](Dataset& d) {
              d.demos[1].obs["tool_pose"] = Numbers({4, 6}, 0);
            }),
            "demo_1/obs/tool_pose: expected 3 rows (one per action), got shape (4, 6)");
  EXPECT_EQ(message([](Dataset& d) {
              d.demos[0].actions.values[3] = std::numeric_limits<double>::quiet_NaN();
            }),
            "demo_0/actions: expected finite numbers, got NaN at flat index 3");
  EXPECT_EQ(message([](Dataset& d) {
              d.demos[0].images["overview_image"].shape = {5, 4, 15, 1};
            }),
            "demo_0/obs/overview_image: expected an image stack of shape (5, H, W, 3), got (5, 4, "
            "15, 1)");
  EXPECT_EQ(message([](Dataset& d) { d.demos[1].next_obs.erase("balls"); }),
            "demo_1/next_obs: expected the same keys and shapes as obs, or no next_obs");
  EXPECT_EQ(message([](Dataset& d) { d.demos[1].obs["a/b"] = Numbers({3}, 0); }),
            "demo_1/obs/a/b: expected a key of letters, digits, '_', '.' and '-'");
  EXPECT_EQ(message([](Dataset& d) { d.valid = {"demo_7"}; }),
            "mask: 'demo_7' is not a demo of the dataset (demo_0 to demo_2)");
  EXPECT_EQ(message([](Dataset& d) { d.valid = {"demo_0"}; }), "mask: 'demo_0' is listed twice");
  EXPECT_EQ(dir.List(), std::vector<std::string>{});  // nothing written
}

TEST(RobomimicDataset, ReaderNamesTheFileForWhatIsNotADataset) {
  ScratchDir dir;
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { ReadDataset(dir.File("none.hdf5")); }),
            dir.File("none.hdf5") + ": no such file");
  dir.Write("text.hdf5", "t,x\n0,1\n");
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { ReadDataset(dir.File("text.hdf5")); }),
            dir.File("text.hdf5") + ": not an HDF5 file (no HDF5 signature)");
  EXPECT_EQ(ThrowMessage<base::InputError>([&] { ReadDataset(dir.path()); }),
            dir.path().string() + ": is a folder, expected an HDF5 file");
}

TEST(RobomimicDataset, ConcurrentWritersAndReadersDoNotInterfere) {
  // HDF5 is not thread-safe; the library's lock makes it so for ltldmp's own calls.
  ScratchDir dir;
  const Dataset dataset = MakeDataset();
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const std::string path = dir.File("t" + std::to_string(t) + ".hdf5");
      for (int i = 0; i < 5; ++i) {
        WriteDataset(path, dataset, true);
        EXPECT_EQ(ReadDataset(path).demos.size(), 3u);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
}

}  // namespace
}  // namespace ltldmp::robomimic
