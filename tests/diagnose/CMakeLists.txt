rheo_add_test(test_diagnose
  SOURCES test_baseline.cpp test_model.cpp test_tares.cpp
  LIBS rheo::diagnose)
# Hundreds of diagnoses over seeds, noise levels and designs: seconds in a release build, but
# minutes under the sanitizers, so they run in the release suite only.
rheo_add_test(test_diagnose_statistics
  SOURCES test_diagnose_visits.cpp
  LIBS rheo::diagnose
  LABEL slow)
# The diagnosis on logs made by the proof's generator (prove/), a code path of its own.
rheo_add_test(test_diagnose_generated
  SOURCES test_diagnose_generated.cpp
  LIBS rheo::diagnose rheo::prove rheo::reduction rheo::profile
  LABEL slow)
# Cases of the blind proof that once went wrong, drawn and diagnosed as `rheo prove` does.
rheo_add_test(test_diagnose_proof_cases
  SOURCES test_diagnose_proof_cases.cpp
  LIBS rheo::diagnose rheo::prove rheo::reduction rheo::profile
  LABEL slow)
