<?xml version='1.0' encoding='ISO-8859-1'?>
<dataset>
<name>seed</name>
<images>
  <image file='a.jpg'>
    <box top='10' left='20' width='100' height='120'>
      <part name='00' x='25' y='30'/>
      <part name='01' x='35' y='40'/>
    </box>
    <box top='200' left='20' width='50' height='50'/>
  </image>
  <image file='b.jpg'/>
</images>
</dataset>
