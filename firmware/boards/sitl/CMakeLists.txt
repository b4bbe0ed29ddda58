# firmware/boards/sitl: targets are defined as the folder's code lands.
