# Fails when a committed generated page differs from what the code produces.
# -DTOOL=<radavoid> -DARGS="config;--keys-markdown" -DPAGE=<docs/configuration.md>
execute_process(COMMAND ${TOOL} ${ARGS} OUTPUT_VARIABLE produced RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TOOL} ${ARGS} failed (${rc})")
endif()
file(READ ${PAGE} committed)
if(NOT produced STREQUAL committed)
  message(FATAL_ERROR "${PAGE} differs from `radavoid ${ARGS}`: regenerate it "
                      "(build/host/bin/radavoid config --keys-markdown > docs/configuration.md)")
endif()
