# fuzz_scpi_response: the SCPI driver's answer parsing and the simulated instrument's
# command parser, the bench's field reply and its instrument on arbitrary text (see the header of fuzz_scpi_response.cpp).
pixelrig_fuzzer(scpi_response SOURCES fuzz_scpi_response.cpp LIBRARIES cage_scpi cage_lab)
