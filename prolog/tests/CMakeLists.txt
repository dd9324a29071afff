# plunit tests of the shipped rule files and of the rule language, run by `ctxsar rules test`
# (added by tests/CMakeLists.txt when this file exists, after the ctxsar target).
foreach(plt context context_free rule_language)
  add_test(NAME plunit_${plt}
           COMMAND $<TARGET_FILE:ctxsar> rules test ${CMAKE_CURRENT_SOURCE_DIR}/${plt}.plt)
  set_tests_properties(plunit_${plt} PROPERTIES LABELS "plunit;prolog")
endforeach()
