<?xml version="1.0" encoding="UTF-8"?>
<!-- kfgrade's near-identical check: JPlag, pinned, and the small program that runs it for the
     class summary (NearIdentical.java). ci/install-jplag.sh builds it into the venv:
     mvn package puts kfgrade-near-identical.jar and every jar it needs in target/jplag/.
     JPlag 4.3.0 is the newest release that runs on Java 17, Debian 12's (5.0 and later need 21). -->
<project xmlns="http://maven.apache.org/POM/4.0.0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://maven.apache.org/POM/4.0.0 https://maven.apache.org/xsd/maven-4.0.0.xsd">
  <modelVersion>4.0.0</modelVersion>
  <groupId>kfgrade</groupId>
  <artifactId>kfgrade-near-identical</artifactId>
  <version>1</version>

  <properties>
    <maven.compiler.release>17</maven.compiler.release>
    <project.build.sourceEncoding>UTF-8</project.build.sourceEncoding>
    <jplag.version>4.3.0</jplag.version>
  </properties>

  <dependencies>
    <dependency><groupId>de.jplag</groupId><artifactId>jplag</artifactId><version>${jplag.version}</version></dependency>
    <!-- cpp: JPlag's C/C++ scanner, the one kfgrade uses; cpp2: its C++14 parser, which
         bench/near_identical_detectors.py measures beside it -->
    <dependency><groupId>de.jplag</groupId><artifactId>cpp</artifactId><version>${jplag.version}</version></dependency>
    <dependency><groupId>de.jplag</groupId><artifactId>cpp2</artifactId><version>${jplag.version}</version></dependency>
    <!-- JPlag logs through SLF4J; its progress lines are of no use to the summary -->
    <dependency><groupId>org.slf4j</groupId><artifactId>slf4j-nop</artifactId><version>2.0.7</version></dependency>
  </dependencies>

  <build>
    <sourceDirectory>.</sourceDirectory>
    <finalName>kfgrade-near-identical</finalName>
    <plugins>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId><artifactId>maven-compiler-plugin</artifactId><version>3.11.0</version>
        <configuration><includes><include>NearIdentical.java</include></includes></configuration>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId><artifactId>maven-jar-plugin</artifactId><version>3.3.0</version>
        <configuration><outputDirectory>${project.build.directory}/jplag</outputDirectory></configuration>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId><artifactId>maven-dependency-plugin</artifactId><version>3.6.1</version>
        <executions>
          <execution>
            <phase>package</phase>
            <goals><goal>copy-dependencies</goal></goals>
            <configuration>
              <includeScope>runtime</includeScope>
              <outputDirectory>${project.build.directory}/jplag</outputDirectory>
            </configuration>
          </execution>
        </executions>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId><artifactId>maven-resources-plugin</artifactId><version>3.3.1</version>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId><artifactId>maven-surefire-plugin</artifactId><version>3.2.2</version>
        <configuration><skip>true</skip></configuration>
      </plugin>
    </plugins>
  </build>
</project>
