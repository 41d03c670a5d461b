rheo_add_test(test_forcelog SOURCES test_read.cpp test_write.cpp test_garbage.cpp test_fast_read.cpp test_pipelined_sink.cpp
              reference_reader.cpp
              LIBS rheo::forcelog rheo::profile)
