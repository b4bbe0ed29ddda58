# firmware/nn: targets are defined as the folder's code lands.
