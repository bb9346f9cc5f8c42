# sov-sim: the scene simulator (issue 2)
