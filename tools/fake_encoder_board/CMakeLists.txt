# fake_encoder_board: writes encoder frames into a pseudo-terminal at a given
# rate, with garbage, dropped bytes, bit flips and lost frames on demand.
add_executable(fake_encoder_board main.cpp)
target_link_libraries(fake_encoder_board PRIVATE seedumi_core CLI11::CLI11 util)
seedumi_layer(fake_encoder_board tools)
seedumi_warnings(fake_encoder_board)
