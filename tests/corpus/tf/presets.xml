<?xml version="1.0" encoding="UTF-8"?>
<MRML>
  <VolumeProperty name="Test-Bone" interpolation="1" shade="1" ambient="0.1" diffuse="0.9" specular="0.2" specularPower="10" scalarOpacity="8 -1000 0 150 0 700 0.8 3000 0.9" gradientOpacity="4 0 1 255 1" colorTransfer="12 -1000 0 0 0 150 0.9 0.6 0.4 3000 1 1 1" effectiveRange="150 700"/>
  <VolumeProperty name="Test &amp; Edge" interpolation="1" shade="0" scalarOpacity="4 0 0 255 1" gradientOpacity="6 0 0 20 1 255 1" colorTransfer="8 0 0 0 0 255 1 1 1"/>
</MRML>
