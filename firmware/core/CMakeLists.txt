# firmware/core: targets are defined as the folder's code lands.
