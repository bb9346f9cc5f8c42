# sov-sim tests
