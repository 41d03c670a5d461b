# rheo::report — what people read: reduced points as JSON/CSV/tables, and gnuplot figures.
rheo_library(report STATIC points.cpp visits.cpp gnuplot.cpp reduction_figure.cpp diagnosis_figure.cpp)
target_link_libraries(rheo_report PUBLIC rheo::reduction rheo::diagnose nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
