<?xml version="1.0" encoding="UTF-8" ?>
<!-- The DDS participant profile of every orienter process (orienter_nodes/nodes/dds_profile.py
     explains why and when it applies). Everything not set here keeps rmw_fastrtps's defaults. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <participant profile_name="orienter_participant" is_default_profile="true">
      <rtps>
        <propertiesPolicy>
          <properties>
            <!-- Match endpoints by type name (what ROS 2 checks anyway, with the type hash in
                 USER_DATA) instead of fetching XTypes type objects over the TypeLookup
                 service first. -->
            <property>
              <name>fastdds.type_propagation</name>
              <value>disabled</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
