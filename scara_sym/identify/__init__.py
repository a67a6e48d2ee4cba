"""Dynamic parameter identification: excitation trajectories, least squares from logged data, the
physically consistent result as a robot file, and the report (issue 12).

    from scara_sym import identify
    exc = identify.design_excitation(robot, duration=10.0, harmonics=5)    # an optimised Fourier excitation
    identify.write_log("excitation.csv", exc.t, exc.q, exc.qd, exc.qdd)    # for the robot's controller
    ident = identify.identify(robot, "DATA.csv", validate="OTHER.csv")     # estimate, consistent, errors
    ident.write("IDENTIFIED.toml")                                         # a complete robot file
    print(identify.report_text(ident))

`robot` is a Robot with the regressor Functions (robot.base_regressor, robot.base_parameters).
The modules, in the order of the work:
    data          the CSV log format, read_log / write_log, DataFileError
    derivatives   qd, qdd from positions: zero-phase Butterworth low-pass (scipy.signal) + differences
    excitation    finite Fourier series at rest at both ends, optimised by IPOPT for the condition number
    regression    the base regressor Function, stacked over samples
    estimate      OLS / WLS with per-joint noise, standard deviations, IdentifiabilityError
    consistent    the closest physically consistent parameters (IPOPT on Cholesky factors; SDP reference)
    robotfile     a RobotSpec written back as a robot file, checked by reading it back
    pipeline      identify(): all of it, and the torque errors per joint
    report        the tables as text and CSV (the plot: scara_sym.plots.identify)
"""
from __future__ import annotations

from .consistent import Consistent, consistent_parameters, sdp_reference
from .data import DataFileError, LogData, read_log, write_log
from .derivatives import joint_derivatives
from .estimate import Estimate, IdentifiabilityError, least_squares
from .excitation import Excitation, design_excitation, fourier
from .pipeline import Identification, identify, torque_errors
from .report import report_text, write_report
from .robotfile import robot_toml, write_robot_file

__all__ = ["Consistent", "consistent_parameters", "sdp_reference", "DataFileError", "LogData", "read_log", "write_log",
           "joint_derivatives", "Estimate", "IdentifiabilityError", "least_squares", "Excitation", "design_excitation",
           "fourier", "Identification", "identify", "torque_errors", "report_text", "write_report", "robot_toml",
           "write_robot_file"]
