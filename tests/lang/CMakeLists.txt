# Tests of weave::lang.
weave_test(test_lang SOURCES diagnostics_test.cpp grammar_test.cpp analyze_test.cpp LIBS weave::lang taocpp::pegtl)
