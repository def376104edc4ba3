# stride-model: model summary and dynamics evaluation as JSON (docs/model.md).
add_executable(stride-model stride_model_main.cpp)
target_link_libraries(stride-model PRIVATE stride::model nlohmann_json::nlohmann_json)
