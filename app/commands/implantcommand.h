// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec implantSpec();

/// `coilpilot implant [LANDMARKS] [--circle-radius-mm R] [--anchors N] [--medium ef30|tissue]
/// [--photo OUT.png] [--profile P] [--seed S] [--report R.json] [--session OUT.coilsession]`: the paper's anchor experiment on the
/// simulated bench in virtual time. Three targets on the motile plate (on a circle of
/// radius R, 12 mm by default — the paper's 24 mm circle read as a diameter — or at three
/// points equally spaced along the LANDMARKS annulus, laid on the plate), N anchors (9)
/// taken in turn, each through Load, Navigate, Contact, Implant and Verify by the scripted
/// operator. Exit 0 when every anchor is implanted with a mean error ≤ 1 mm and the contact
/// force stayed ≤ 5.5 N; 1 when not (the reason on stderr); 2 on bad input.
int runImplantCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
