<?xml version='1.0' encoding='UTF-8'?>
<!-- PlotJuggler layout for turboshaft's bags (File > Load layout, then open the bag):
     health true (black) and estimated, SMC and HPP of the real engine (black) and the onboard
     model, the flight. Checked by tests/ros/test_layouts.py against the project's messages. -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab containers="1" tab_name="turboshaft">
   <Container>
    <DockSplitter orientation="|" sizes="0.5;0.5" count="2">
    <DockSplitter orientation="-" sizes="0.333;0.333;0.334" count="3">
     <DockArea name="D_com">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/health/d_com" color="#000000"/>
       <curve name="/adaptive/health/health/d_com" color="#1f77b4"/>
      </plot>
     </DockArea>
     <DockArea name="D_gas">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/health/d_gas" color="#000000"/>
       <curve name="/adaptive/health/health/d_gas" color="#ff7f0e"/>
      </plot>
     </DockArea>
     <DockArea name="D_pow">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/health/d_pow" color="#000000"/>
       <curve name="/adaptive/health/health/d_pow" color="#2ca02c"/>
      </plot>
     </DockArea>
    </DockSplitter>
    <DockSplitter orientation="-" sizes="0.333;0.333;0.334" count="3">
     <DockArea name="SMC">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/smc" color="#000000"/>
       <curve name="/adaptive/output/smc" color="#9467bd"/>
      </plot>
     </DockArea>
     <DockArea name="HPP">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/hpp" color="#000000"/>
       <curve name="/adaptive/output/hpp" color="#8c564b"/>
      </plot>
     </DockArea>
     <DockArea name="flight">
      <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
       <range left="0" right="1" top="1" bottom="0"/>
       <limitY/>
       <curve name="/engine/state/altitude" color="#7f7f7f"/>
       <curve name="/engine/state/forward_speed" color="#17becf"/>
      </plot>
     </DockArea>
    </DockSplitter>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="DataLoad MCAP"/>
 </Plugins>
</root>
