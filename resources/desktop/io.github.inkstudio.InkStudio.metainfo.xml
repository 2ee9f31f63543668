<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.inkstudio.InkStudio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>Apache-2.0</project_license>
  <name>InkStudio</name>
  <summary>Rearrange a robot's workspace and draw conductive-ink circuits</summary>
  <description>
    <p>
      InkStudio is a desktop and command-line tool for a robot that rearranges its workspace,
      removing obstacles and bridging forbidden zones with ramps, and then draws conductive-ink
      circuits that connect its electrodes to a power source.
    </p>
    <p>
      Researchers author scenes, train Transporter pick-and-place policies and debug them by
      their heatmaps; an operator previews the 3D ink path, approves the plan and streams it to
      the arm and the ink pump over serial (GRBL 1.1 protocol).
    </p>
  </description>
  <developer_name>The InkStudio developers</developer_name>
  <launchable type="desktop-id">io.github.inkstudio.InkStudio.desktop</launchable>
  <provides>
    <binary>inkstudio</binary>
    <binary>inkctl</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-23"/>
  </releases>
</component>
