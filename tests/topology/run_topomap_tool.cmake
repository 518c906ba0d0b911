# Runs qaview-topomap on a small hand-written map: a 6 m x 4 m room (PGM P2, 0.1 m cells).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(rows "")
foreach(y RANGE 39)
  set(row "")
  foreach(x RANGE 59)
    if(x EQUAL 0 OR y EQUAL 0 OR x EQUAL 59 OR y EQUAL 39)
      string(APPEND row "0 ")
    else()
      string(APPEND row "254 ")
    endif()
  endforeach()
  string(APPEND rows "${row}\n")
endforeach()
file(WRITE ${WORK}/room.pgm "P2\n60 40\n255\n${rows}")
file(WRITE ${WORK}/room.yaml "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
file(WRITE ${WORK}/params.yaml "min_obstacle_dist: 0.3\noptimal_view_dist: 1.0\nmin_voronoi_dist: 0.25\nobstacle_cost_scaling: 5.0\nview_cost_scaling: 5.0\ncenter_cost_scaling: 10.0\nsweeps: 20\n")

execute_process(COMMAND ${TOOL} --map ${WORK}/room.yaml --params ${WORK}/params.yaml --seed 3 --start 3,2
  --out ${WORK}/t.yaml --json ${WORK}/t.json --geojson ${WORK}/t.geojson --png ${WORK}/t.png --stats
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "qaview-topomap failed (${rc}): ${out} ${err}")
endif()
foreach(f t.yaml t.json t.geojson t.png)
  if(NOT EXISTS ${WORK}/${f})
    message(FATAL_ERROR "qaview-topomap did not write ${f}")
  endif()
endforeach()
if(NOT out MATCHES "violations: 0 places")
  message(FATAL_ERROR "unexpected statistics: ${out}")
endif()

# --stats on the map it wrote gives the same statistics.
execute_process(COMMAND ${TOOL} --map ${WORK}/room.yaml --params ${WORK}/params.yaml --topomap ${WORK}/t.yaml --stats
  RESULT_VARIABLE rc OUTPUT_VARIABLE out2 ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out2 STREQUAL out)
  message(FATAL_ERROR "--topomap --stats differs (${rc}): '${out2}' vs '${out}' ${err}")
endif()

# A start point in the wall fails with the parameter named, and writes nothing.
execute_process(COMMAND ${TOOL} --map ${WORK}/room.yaml --start 0.05,0.05 --out ${WORK}/bad.yaml --png ${WORK}/bad.png
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "start_point")
  message(FATAL_ERROR "a bad start point should fail naming start_point (${rc}): ${err}")
endif()
file(GLOB left ${WORK}/bad*)
if(left)
  message(FATAL_ERROR "a failed run left files: ${left}")
endif()

# Zero sweeps is refused, naming the parameter.
execute_process(COMMAND ${TOOL} --map ${WORK}/room.yaml --sweeps 0 --out ${WORK}/bad.yaml
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "sweeps")
  message(FATAL_ERROR "--sweeps 0 should fail naming sweeps (${rc}): ${err}")
endif()
