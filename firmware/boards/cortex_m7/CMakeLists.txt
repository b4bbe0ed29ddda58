# firmware/boards/cortex_m7: targets are defined as the folder's code lands.
