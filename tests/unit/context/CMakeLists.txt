ctxsar_test(context_snapshot_json_test SOURCES snapshot_json_test.cpp LINKS ctxsar::context)
ctxsar_test(context_reasoner_test SOURCES reasoner_test.cpp LINKS ctxsar::context)
target_include_directories(context_reasoner_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
