<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<component type="desktop-application">
  <id>io.coilpilot.CoilPilot</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>BSD-3-Clause</project_license>
  <name>CoilPilot</name>
  <summary>Bench console for a soft robotic catheter that implants coiled anchors</summary>
  <description>
    <p>
      CoilPilot drives a stacked balloon actuator: it imports tricuspid annulus landmarks
      from 3D Slicer, fits and traces closed paths with a closed-loop planner, hands the
      last millimetres to the keyboard, watches the anchor's torque until it self-releases,
      and measures each anchor's implant error from a photo. It runs on a realistic
      simulated bench by default.
    </p>
  </description>
  <launchable type="desktop-id">coilpilot.desktop</launchable>
  <provides>
    <binary>coilpilot</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-12"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
