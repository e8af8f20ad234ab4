# seedumi_drivers_serial: the encoder board over USB serial (Qt SerialPort).
# Its own library so only what talks to serial ports links Qt6::SerialPort.
add_library(seedumi_drivers_serial STATIC serial_encoder_source.cpp serial_rig.cpp)
seedumi_layer(seedumi_drivers_serial drivers)
target_link_libraries(seedumi_drivers_serial PUBLIC seedumi_drivers seedumi_core
                      PRIVATE Qt6::SerialPort Qt6::Core)
seedumi_warnings(seedumi_drivers_serial)

# The board emulator on a pty, for demos and manual checks of `seedumi encoders`.
add_subdirectory(${PROJECT_SOURCE_DIR}/tools/fake_encoder_board
                 ${PROJECT_BINARY_DIR}/tools/fake_encoder_board)

