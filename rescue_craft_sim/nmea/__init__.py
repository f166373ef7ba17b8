"""IEC 61162-1 (NMEA 0183) sentences and IEC 61162-450 datagrams (pure: the standard library only).

:mod:`rescue_craft_sim.nmea.sentences` frames and parses sentences (checksum, fields, the
82-character limit) and the -450 datagrams with their tag blocks;
:mod:`rescue_craft_sim.nmea.alert_sentences` the bridge alert sentences (ALF, ALC, ARC, HBT
out; ACN in); :mod:`rescue_craft_sim.nmea.sensor_sentences` what the ship's gyro and motion
reference unit send (HDT, THS, TSS1, $PSXN,23 and $PSXN,24). Field layouts and their
sources: docs/bridge_alerts.md.
"""
