# Tests of verification cases that are also unit tests of the solver (label unit, in CI).
perisif_add_test(NAME test_plate_tension LABELS unit SOURCES test_plate_tension.cpp
                 LIBS perisif_verification)
# The campaign's launcher templates (unit).
perisif_add_test(NAME test_launcher LABELS unit SOURCES test_launcher.cpp
                 LIBS perisif_verification)
# Every run of every campaign level passes the scene reader (unit).
perisif_add_test(NAME test_campaign_plan LABELS unit SOURCES test_campaign_plan.cpp
                 LIBS perisif_verification)
