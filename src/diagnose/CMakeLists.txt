# avatar_diagnose: model discrepancy against measured triaxial tests: measured data readers,
# curve features, discrepancies with their confidence, the registry of model extensions and the
# calibration that measures each one's gain.
add_library(avatar_diagnose
  bayesian_optimiser.cpp
  curve_features.cpp
  diagnosis.cpp
  dem_simulator.cpp
  grain_library.cpp
  diagnosis_figures.cpp
  discrepancy.cpp
  measured_test.cpp
  mechanisms.cpp
  observations.cpp
  simulation_checkpoint.cpp)
add_library(avatar::diagnose ALIAS avatar_diagnose)
target_link_libraries(avatar_diagnose PUBLIC avatar_analysis avatar_dem PRIVATE avatar_plot avatar_warnings)
