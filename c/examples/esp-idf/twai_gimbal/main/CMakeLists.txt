idf_component_register(SRCS "twai_gimbal.c" INCLUDE_DIRS "." PRIV_REQUIRES driver)
