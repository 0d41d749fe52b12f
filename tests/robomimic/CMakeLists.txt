# Tests of robomimic/: the HDF5 layout written and read back (files that h5py writes and reads
# are tested from Python, tests/python/test_hdf5.py).
add_executable(ltldmp_robomimic_test dataset_test.cc)
target_link_libraries(ltldmp_robomimic_test PRIVATE ltldmp::robomimic GTest::gmock
                                                    GTest::gtest_main)
ltldmp_target_defaults(ltldmp_robomimic_test)
gtest_discover_tests(ltldmp_robomimic_test TEST_PREFIX "robomimic." DISCOVERY_TIMEOUT 60)
