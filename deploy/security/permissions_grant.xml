    <!-- One grant per identity (template; make_certs.sh fills @NAME@, @SUBJECT@,
         @NOT_BEFORE@, @NOT_AFTER@, @DOMAIN_MIN@, @DOMAIN_MAX@, @TOPICS@).
         @TOPICS@ is MQA_CERT_TOPICS, "rt/*" by default: every mqa topic. -->
    <grant name="@NAME@">
      <subject_name>@SUBJECT@</subject_name>
      <validity>
        <not_before>@NOT_BEFORE@</not_before>
        <not_after>@NOT_AFTER@</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range>
        </domains>
        <publish>
          <topics><topic>@TOPICS@</topic></topics>
        </publish>
        <subscribe>
          <topics><topic>@TOPICS@</topic></topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
