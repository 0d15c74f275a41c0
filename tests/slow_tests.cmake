# The tests that take more than about 5 s on two shared cores (gtest's own times of each test,
# Release build): LABELS slow beside their layer's, so that `ctest -LE slow` runs the quick ones.
# Read by ctest after the discovered tests (TEST_INCLUDE_FILES, CMakeLists.txt).
set_tests_properties(KnownTruth.OutputErrorRecoversQuanserMotorFriction PROPERTIES LABELS "identify;slow")
set_tests_properties(ShippedSpecs.TunedDesignsCostLessThanThePapers PROPERTIES LABELS "tune;slow")
set_tests_properties(TuneFiles.WithinTwoPercentOfADenseGrid PROPERTIES LABELS "tune;slow")
set_tests_properties(ShippedFiles.VerifyOutcomeMatchesWhatEachFileStates PROPERTIES LABELS "verify;slow")
set_tests_properties(KnownTruth.OutputErrorRecoversThePelicansPayloadOnTheChain PROPERTIES LABELS "identify;slow")
