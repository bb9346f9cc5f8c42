# Every dependency comes from a Debian 12 package (scripts/debian-packages.txt lists them).
find_package(SovOpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d video)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
