# Tests of the world module.
qaview_add_test(test_world_batch_insert test_batch_insert.cpp)
qaview_add_test(test_world_csv test_csv.cpp)
qaview_add_test(test_world_information_field test_information_field.cpp)
qaview_add_test(test_world_knowledge_base test_knowledge_base.cpp)
qaview_add_test(test_world_map_formats test_map_formats.cpp)
qaview_add_test(test_world_map_pixels test_map_pixels.cpp)
qaview_add_test(test_world_occupancy_map test_occupancy_map.cpp)
qaview_add_test(test_world_octree_projection test_octree_projection.cpp)
qaview_add_test(test_world_prior test_prior.cpp)
qaview_add_test(test_world_rasterize test_rasterize.cpp)
qaview_add_test(test_world_semantic_map test_semantic_map.cpp)
qaview_add_test(test_world_voxel_map test_voxel_map.cpp)
qaview_add_test(test_world_world_manifest test_world_manifest.cpp)
qaview_add_real_data_test(world_real_occupancy_map real_occupancy_map.cpp)
qaview_add_real_data_test(world_real_region real_region.cpp)
qaview_add_real_data_test(world_real_voxel_map real_voxel_map.cpp)

# test_world_knowledge_base writes non-qaview / wrong-version SQLite files with the SQLite API.
target_link_libraries(test_world_knowledge_base PRIVATE SQLite::SQLite3)
# test_world_map_formats writes JPEG, TIFF, GIF, ... images with GraphicsMagick.
target_link_libraries(test_world_map_formats PRIVATE PkgConfig::GMPP)
# test_world_imdf (the imdf component) writes the IMDF archive it converts with nlohmann::json.
if(TARGET qaview::imdf)
  qaview_add_test(test_world_imdf test_imdf.cpp)
  target_link_libraries(test_world_imdf PRIVATE qaview::imdf nlohmann_json::nlohmann_json)
else()
  message(STATUS "qaview: test_world_imdf skipped (QAVIEW_WITH_IMDF=OFF)")
endif()
