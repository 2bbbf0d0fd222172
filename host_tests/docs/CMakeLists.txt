# The generated benchmark page, docs/benchmarks.md (tools/bench_page.sh renders
# it from tools/bench's lines and tools/bench_targets.tsv, and embeds the lines).
#  host:    the page is exactly what the generator makes of its own lines (no hand
#           edit), no other page quotes a figure, and those checks can fail;
#  qemu-m4: the benchmark image run now gives the page's instruction counts and
#           sizes, figure for figure (about 5 s under QEMU);
#  xmc4700: the image's flash, RAM and stack sizes are the page's.
# After a change that moves a figure: tools/bench --write-docs.
set(page ${CMAKE_SOURCE_DIR}/docs/benchmarks.md)
set(render ${CMAKE_SOURCE_DIR}/tools/bench_page.sh)
set(image_sizes "^(flash|ram|stack)_bytes$")
if(RADAVOID_PLATFORM STREQUAL "host")
  add_test(NAME docs_benchmarks_page_is_generated COMMAND bash ${render} --check ${page})
  add_test(NAME docs_benchmarks_page_checks_can_fail
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_page_checks_fail.sh)
elseif(RADAVOID_PLATFORM STREQUAL "qemu-m4")
  set(out ${CMAKE_CURRENT_BINARY_DIR}/bench_output.txt)
  add_test(NAME docs_benchmarks_page_matches_qemu
           COMMAND bash -c "bash '${CMAKE_SOURCE_DIR}/tools/qemu-run.sh' '$<TARGET_FILE:radavoid_bench>' > '${out}' && bash '${render}' --compare '${page}' '${out}' --except '${image_sizes}'")
  set_tests_properties(docs_benchmarks_page_matches_qemu PROPERTIES TIMEOUT 120)
elseif(RADAVOID_PLATFORM STREQUAL "xmc4700")
  set(out ${CMAKE_CURRENT_BINARY_DIR}/image_sizes.txt)
  add_test(NAME docs_benchmarks_page_matches_image_sizes
           COMMAND bash -c "bash '${CMAKE_SOURCE_DIR}/tools/bench' --sizes '$<TARGET_FILE:radavoid_position2go>' > '${out}' && bash '${render}' --compare '${page}' '${out}' --only '${image_sizes}'")
endif()
