<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.stereoavoid.StereoAvoid</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>StereoAvoid</name>
  <summary>Obstacle avoidance for mobile robots from a stereo camera alone</summary>
  <description>
    <p>
      StereoAvoid turns the disparity map of a stereo camera into a direction: it splits the map
      into left, center and right windows and applies the mean, threshold and multi-threshold
      methods of Kostavelis, Nalpantidis and Gasteratos to suggest forward, left, right or turn around.
    </p>
  </description>
  <launchable type="desktop-id">stereo-avoid.desktop</launchable>
  <provides><binary>stereo-avoid</binary></provides>
  <categories><category>Science</category><category>Robotics</category></categories>
</component>
