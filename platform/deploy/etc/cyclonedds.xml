<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration of midaas-fcs and midaas-plant (CYCLONEDDS_URI in their units).
     The sensor and pilot topics go over the network interface Cyclone picks (the first
     multicast-capable one). Both nodes on one board: replace the NetworkInterface line with
     <NetworkInterface name="lo"/>, set AllowMulticast to false and add
     <Discovery><Peers><Peer address="127.0.0.1"/></Peers></Discovery>
     (the loopback configuration of midaas-fcs and midaas-plant). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
    </General>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
