# ESP-IDF project: an ESP32 (any TWAI-capable chip) polls a DJI RS gimbal's attitude over
# TWAI with libdjir. Build: idf.py set-target esp32c3 && idf.py build flash monitor
cmake_minimum_required(VERSION 3.16)
include($ENV{IDF_PATH}/tools/cmake/project.cmake)
project(twai_gimbal)
