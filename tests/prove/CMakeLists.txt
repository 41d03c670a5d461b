rheo_add_test(test_prove
  SOURCES test_effects.cpp test_score.cpp
  LIBS rheo::prove rheo::reduction rheo::forcelog rheo::profile)

# Whole cases: each truth records its design noise-free many times over (the detection limit, the
# calibration's response, the look-alikes' best mimic), about a minute in all in a release build
# and beyond the sanitizer run's time limit, so they run with the release tests only.
rheo_add_test(test_prove_cases
  SOURCES test_cases.cpp
  LIBS rheo::prove rheo::reduction rheo::forcelog rheo::profile
  LABEL slow)
