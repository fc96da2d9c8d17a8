# mqa-qa-node configuration (validated at load).
dds:
  health_period_s: 1.0
qa:
  vocabulary: ""                  # "" = deploy/question_vocabulary.yaml
  catalogue: ""                   # "" = $MQA_CATALOGUE or deploy/catalogue.yaml
  queue_size: 4                   # questions waiting behind the one exploring; more: ERROR "queue full"
  health_timeout_s: 3.0           # a required component silent this long on rt/mqa/health: ERROR
  required_components: [planner, graph_store]
  exploration_timeout_s: 300      # no DONE/FAILED from the planner by then: ERROR
  graph_timeout_s: 10             # no scene graph at the status step by then: ERROR
  planner: ""                     # ExplorationRequest.planner; "" = the planner's default
