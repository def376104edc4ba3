# stride-campaign with real runs (stride-plant + stride-wbc over DDS, lockstep, each run in its own
# network namespace). Domains: the campaign range 210-214 (runs in their own namespaces use 210).
if(TARGET stride-plant AND TARGET stride-wbc)
  add_test(NAME test_campaign
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign.sh ${CMAKE_BINARY_DIR}/bin
            ${CMAKE_BINARY_DIR}/campaign_test)
  stride_label_test(test_campaign integration planners)
  set_tests_properties(test_campaign PROPERTIES TIMEOUT 300)

  # two local workers over ssh (ports 22210, 22211 on 127.0.0.1)
  add_test(NAME test_campaign_parallel_ssh
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_parallel_ssh.sh ${CMAKE_BINARY_DIR}/bin
            ${CMAKE_BINARY_DIR}/campaign_ssh_test 22210)
  stride_label_test(test_campaign_parallel_ssh integration planners)
  set_tests_properties(test_campaign_parallel_ssh PROPERTIES TIMEOUT 240 SKIP_REGULAR_EXPRESSION "SKIP:")
endif()
