# stride-campaign: the disturbance campaign (Python 3 from Debian; figures with matplotlib). The
# configured copy in bin/ knows the source tree and the binaries of this build.
set(STRIDE_BIN_DIR ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
configure_file(stride_campaign.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/stride-campaign @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                WORLD_READ WORLD_EXECUTE)
configure_file(campaign_figures.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/campaign_figures.py COPYONLY)
